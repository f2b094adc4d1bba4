name: a second object that is not visible leaves the call as it is
description: >
  The container named in the request is nowhere in the scene: the call goes out as the
  paper defines it, grounded only in the pointed object.
scene: cutlery
turns:
  - point: [4]
  - user: "put this in the bowl"
    expect_call: "insert #bottle, bowl"
    expect_grounded: 4
    expect_state: resolved
