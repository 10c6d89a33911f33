# Jealous husbands with a boat for three: no woman may be with another man
# unless her husband is there too, on either bank or in the boat. The rowers
# of one crossing are a set: 'distinct' and 'unordered' ground each set of
# two or three people once, not once per order (docs/language.md, 2.7).
domain: jealous-husbands-boat-3
types:
  person: object
  man: person
  woman: person
  bank: object
predicates:
  at: [person, bank]
  boat-at: [bank]
  opposite: [bank, bank]    # static
  married: [man, woman]     # static
actions:
  row-one:
    parameters: {p: person, from: bank, to: bank}
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - at(?p, ?from)
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - not at(?p, ?from)
      - at(?p, ?to)
  row-two:
    parameters: {a: person, b: person, from: bank, to: bank}
    distinct: [a, b]
    unordered: [a, b]       # one grounding per pair of rowers, not per order
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - at(?a, ?from)
      - at(?b, ?from)
      - "forall ?h ?m - man, ?w - woman:
           married(?h, ?w) and (?w = ?a or ?w = ?b) and (?m = ?a or ?m = ?b) and ?m != ?h
           implies (?h = ?a or ?h = ?b)"
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - not at(?a, ?from)
      - not at(?b, ?from)
      - at(?a, ?to)
      - at(?b, ?to)
  row-three:
    parameters: {a: person, b: person, c: person, from: bank, to: bank}
    distinct: [a, b, c]
    unordered: [a, b, c]
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - at(?a, ?from)
      - at(?b, ?from)
      - at(?c, ?from)
      - "forall ?h ?m - man, ?w - woman:
           married(?h, ?w) and (?w = ?a or ?w = ?b or ?w = ?c) and (?m = ?a or ?m = ?b or ?m = ?c) and ?m != ?h
           implies (?h = ?a or ?h = ?b or ?h = ?c)"
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - not at(?a, ?from)
      - not at(?b, ?from)
      - not at(?c, ?from)
      - at(?a, ?to)
      - at(?b, ?to)
      - at(?c, ?to)
constraints:
  jealousy: >
    forbid exists ?w - woman, ?h ?m - man, ?s - bank:
      married(?h, ?w) and at(?w, ?s) and at(?m, ?s) and not at(?h, ?s)
