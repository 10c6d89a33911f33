# Jealous husbands: three couples cross a river in a boat for two. No woman
# may be with another man unless her husband is there too, on either bank or
# in the boat.
domain: jealous-husbands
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
  row-alone:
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
  row-couple:
    parameters: {h: man, w: woman, from: bank, to: bank}
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - married(?h, ?w)
      - at(?h, ?from)
      - at(?w, ?from)
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - not at(?h, ?from)
      - not at(?w, ?from)
      - at(?h, ?to)
      - at(?w, ?to)
  row-men:
    parameters: {a: man, b: man, from: bank, to: bank}
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - at(?a, ?from)
      - at(?b, ?from)
      - ?a != ?b
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - not at(?a, ?from)
      - not at(?b, ?from)
      - at(?a, ?to)
      - at(?b, ?to)
  row-women:
    parameters: {a: woman, b: woman, from: bank, to: bank}
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - at(?a, ?from)
      - at(?b, ?from)
      - ?a != ?b
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - not at(?a, ?from)
      - not at(?b, ?from)
      - at(?a, ?to)
      - at(?b, ?to)
constraints:
  jealousy: >
    forbid exists ?w - woman, ?h ?m - man, ?s - bank:
      married(?h, ?w) and at(?w, ?s) and at(?m, ?s) and not at(?h, ?s)
