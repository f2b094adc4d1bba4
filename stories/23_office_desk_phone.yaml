name: a two-word COCO label through a synonym ("phone")
description: >
  On the office desk the phone and the mouse are pointed at; "my phone" names the cell phone.
scene: office_desk
turns:
  - point: [2, 5]
  - user: "can you pass me my phone?"
    expect_call: "carry #cell phone"
    expect_grounded: 2
    expect_state: resolved
