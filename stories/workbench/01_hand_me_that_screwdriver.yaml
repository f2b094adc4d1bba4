name: two screwdrivers and "hand me that screwdriver", answered with a colour
description: >
  The done-when dialog of the workbench: the user points at both screwdrivers and names the
  screwdriver, so the hint names more than one candidate. The robot asks which one; "the red
  one" picks the red screwdriver by its pixels.
domain: workbench
scene: drill_and_screwdrivers
turns:
  - point: [1, 2]
  - user: "hand me that screwdriver"
    expect: "I see multiple screwdrivers. Which screwdriver do you mean?"
    expect_kind: question
    expect_state: awaiting_clarification
  - user: "the red one"
    expect_call: "carry #screwdriver"
    expect_grounded: 1
    expect_state: resolved
