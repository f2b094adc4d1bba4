name: "\"toss this\", \"clean this thing\" without a gesture ask to point"
description: >
  "toss this" and "clean this thing" refer to an object only by pointing. Without a gesture
  the robot asks for one instead of issuing a call with a meaningless argument; an argument
  that names nothing ("thing") is the pointed slot, so the gesture grounds it.
scene: kitchen_table
turns:
  - point: none
  - user: "toss this"
    expect: "I do not see you pointing. Please point exactly to the object you refer to."
    expect_state: awaiting_clarification
  - point: [7]
    after: 1.0
    expect_call: "throw #knife"
    expect_grounded: 7
    expect_state: resolved
  - point: none
    after: 5.0
  - user: "clean this thing"
    expect: "I do not see you pointing. Please point exactly to the object you refer to."
    expect_state: awaiting_clarification
  - point: [6]
    after: 1.0
    expect_call: "wash #bowl"
    expect_grounded: 6
    expect_state: resolved
