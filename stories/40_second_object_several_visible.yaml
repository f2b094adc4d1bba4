name: the second object is looked up in the scene and asked about when several are visible
description: >
  The pointed object goes into a container that the scene has twice: the robot asks which
  one, in the style of the seven responses, and a described answer resolves it. The API call
  is the paper's; the container's box is extra information on the result.
scene: kitchen_table
turns:
  - point: [2]
  - user: "place this in the bowl"
    expect: "Which bowl do you mean?"
    expect_state: awaiting_clarification
  - user: "the blue one"
    expect_call: "insert #banana, bowl"
    expect_grounded: 2
    expect_state: resolved
