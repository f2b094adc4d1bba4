name: "confirmation: no moves on to the next candidate"
description: >
  Two cups, "bring me that" -> "Which cup do you mean?" -> "the red one" -> "Do you mean the
  red cup?" -> "no" -> "Do you mean the green cup?" -> "yes" -> carry the green cup.
scene: kitchen_table
config:
  confirm: true
turns:
  - point: [3, 4]
  - user: "bring me that"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - user: "the red one"
    expect: "Do you mean the red cup?"
    expect_state: awaiting_confirmation
  - user: "no"
    expect: "Do you mean the green cup?"
    expect_kind: confirmation
    expect_state: awaiting_confirmation
  - user: "yes"
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
