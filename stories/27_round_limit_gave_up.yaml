name: the round limit is reached and the robot gives up
description: >
  With max_rounds 2, the user keeps answering "the cup" to "Which cup do you mean?": the
  answer fits both cups, so after two clarification rounds the robot gives up.
scene: kitchen_table
config:
  max_rounds: 2
turns:
  - point: [3, 4]
  - user: "please bring me that"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - user: "the cup"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - user: "the cup, I said"
    expect_kind: gave_up
    expect: "Sorry, I still cannot tell which object you mean. Let's start again: please point exactly to it and tell me what to do."
    expect_state: gave_up
  - point: [4]
    after: 6.0
  - user: "please bring me that"
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
