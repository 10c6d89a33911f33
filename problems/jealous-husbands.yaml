# Three couples on the left bank, the boat with them.
problem: three-couples
domain: jealous-husbands
objects:
  man: [adam, bert, carl]
  woman: [alice, beth, cleo]
  bank: [left, right]
init:
  - boat-at(left)
  - opposite(left, right)
  - opposite(right, left)
  - married(adam, alice)
  - married(bert, beth)
  - married(carl, cleo)
  - at(adam, left)
  - at(bert, left)
  - at(carl, left)
  - at(alice, left)
  - at(beth, left)
  - at(cleo, left)
goal: "forall ?p - person: at(?p, right)"
