name: pliers and a wrench and "pass me that tool", answered with a description
description: >
  Two different tools and a category word, which is no hint: the robot asks to point or
  describe; "the blue one" picks the pliers.
domain: workbench
scene: toolbox_bench
turns:
  - point: [2, 3]
  - user: "pass me that tool"
    expect: "Please point exactly to the object you refer to or describe it."
    expect_state: awaiting_clarification
  - user: "the blue one"
    expect_call: "carry #pliers"
    expect_grounded: 2
    expect_state: resolved
