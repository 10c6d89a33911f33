# Missionaries and cannibals: the boat carries ?m missionaries and ?c
# cannibals, at least one and at most the problem's capacity. On neither bank
# may the cannibals outnumber the missionaries, if there are any missionaries.
domain: missionaries-and-cannibals
types: [bank]
predicates:
  boat-at: [bank]
  opposite: [bank, bank]
functions:
  missionaries: [bank]
  cannibals: [bank]
numbers:
  capacity: 2
actions:
  cross:
    parameters:
      m: 0..capacity
      c: 0..capacity
      from: bank
      to: bank
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - ?m + ?c >= 1 and ?m + ?c <= capacity
      - missionaries(?from) >= ?m
      - cannibals(?from) >= ?c
      # the boat itself: cannibals may not outnumber missionaries aboard
      - ?m = 0 or ?m >= ?c
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - missionaries(?from) -= ?m
      - missionaries(?to) += ?m
      - cannibals(?from) -= ?c
      - cannibals(?to) += ?c
constraints:
  outnumbered: >
    forbid exists ?b - bank:
      missionaries(?b) > 0 and cannibals(?b) > missionaries(?b)
