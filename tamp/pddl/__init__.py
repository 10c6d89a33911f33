"""PDDL in and out: read PDDL into tamp's model, write tamp's model as PDDL."""
