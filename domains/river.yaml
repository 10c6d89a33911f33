# The wolf, the goat and the cabbage: the farmer's boat carries one item.
# (Lists of expressions use '- ' lines: YAML would split '[at(?x, ?b)]' at its comma.)
domain: river-crossing
types: [item, bank]
predicates:
  at: [item, bank]
  farmer-at: [bank]
  opposite: [bank, bank]    # static: never changed by an action
  eats: [item, item]        # static
actions:
  carry:
    parameters: {x: item, from: bank, to: bank}
    precondition:
      - farmer-at(?from)
      - at(?x, ?from)
      - opposite(?from, ?to)
    effect:
      - not farmer-at(?from)
      - farmer-at(?to)
      - not at(?x, ?from)
      - at(?x, ?to)
    skill: transfer(?x, ?from, ?to)
  cross:
    parameters: {from: bank, to: bank}
    precondition: farmer-at(?from) and opposite(?from, ?to)
    effect:
      - not farmer-at(?from)
      - farmer-at(?to)
    skill: move-empty(?from, ?to)
constraints:
  unattended-meal: >
    forbid exists ?a ?b - item, ?s - bank:
      eats(?a, ?b) and at(?a, ?s) and at(?b, ?s) and not farmer-at(?s)
