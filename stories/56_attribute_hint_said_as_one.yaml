name: a describing word used as the hint is said as "the green one"
description: >
  "give me the green one" while pointing at a bowl and a knife, neither green: the response
  names what the user said as "the green one", not "the green".
scene: kitchen_table
turns:
  - point: [5, 7]
  - user: "give me the green one"
    expect: "I only see a bowl and a knife. Please point exactly to the green one."
    expect_state: awaiting_clarification
