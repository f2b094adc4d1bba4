name: "\"I cannot see the X\" only for an object the scene does not hold"
description: >
  The DESIGN §3 responses that say the robot cannot see the named object are said when the
  scene holds no such object: a gesture that hits nothing, then a gesture at one other
  object. Pointing at the cup then says what the robot does see.
scene: fruit_bowl
turns:
  - point: []
  - user: "hand me that cup"
    expect: "I cannot see the cup. Please point exactly to it."
    expect_state: awaiting_clarification
  - point: [4]
    after: 5.0
    expect_kind: none
  - user: "hand me that cup"
    expect: "I cannot see the cup, but I see a bowl. Please point exactly to the cup."
    expect_state: awaiting_clarification
