name: the reason for a request is not the request
description: >
  "pass me the scissors, I need to cut some paper": the request addressed to the robot is
  "pass me"; "cut" is the user's reason. The call is a delivery, not `cut #scissors`. The
  same holds with the reason first, and for a purpose ("... to cut the paper").
scene:
  name: office_desk
  pointed: [4]
turns:
  - user: "pass me the scissors, I need to cut some paper"
    expect_call: "carry #scissors"
    expect_grounded: 4
    expect_state: resolved
  - user: "I want to cut some paper, can you hand me the scissors?"
    expect_call: "carry #scissors"
    expect_grounded: 4
    expect_state: resolved
  - user: "hand me the scissors to cut the paper"
    expect_call: "carry #scissors"
    expect_grounded: 4
    expect_state: resolved
