problem: big
domain: bigrange
goal: seen(299)
