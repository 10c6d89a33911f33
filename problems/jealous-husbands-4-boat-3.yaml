# Four couples on the left bank, the boat (for three) with them; the optimum is 9 crossings.
problem: four-couples
domain: jealous-husbands-boat-3
objects:
  man: [adam, bert, carl, dave]
  woman: [alice, beth, cleo, dora]
  bank: [left, right]
init:
  - boat-at(left)
  - opposite(left, right)
  - opposite(right, left)
  - married(adam, alice)
  - married(bert, beth)
  - married(carl, cleo)
  - married(dave, dora)
  - at(adam, left)
  - at(bert, left)
  - at(carl, left)
  - at(dave, left)
  - at(alice, left)
  - at(beth, left)
  - at(cleo, left)
  - at(dora, left)
goal: "forall ?p - person: at(?p, right)"
