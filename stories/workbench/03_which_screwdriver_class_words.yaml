name: two screwdrivers and "give me that", answered with a colour
description: >
  No hint and two candidates of one label: "Which screwdriver do you mean?" The answer "the
  yellow one" picks the second screwdriver.
domain: workbench
scene: drill_and_screwdrivers
turns:
  - point: [1, 2]
  - user: "could you give me that?"
    expect: "Which screwdriver do you mean?"
    expect_state: awaiting_clarification
  - user: "the yellow one"
    expect_call: "carry #screwdriver"
    expect_grounded: 2
    expect_state: resolved
