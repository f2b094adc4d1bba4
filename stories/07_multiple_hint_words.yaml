name: the named object is pointed at twice, answered with a colour
description: >
  Two cups and a bowl are pointed at and the user says "that cup": "I see multiple cups.
  Which cup do you mean?" "The red one" keeps the red cup; the NLU re-runs on the original
  query and grounds it.
scene: kitchen_table
turns:
  - point: [3, 4, 5]
  - user: "hand me that cup"
    expect: "I see multiple cups. Which cup do you mean?"
    expect_kind: question
    expect_state: awaiting_clarification
  - user: "the red one"
    expect_call: "carry #cup"
    expect_grounded: 3
    expect_state: resolved
