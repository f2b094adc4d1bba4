name: one visible second object is grounded at once
description: >
  With one container in the scene the call goes out at once, and the container's box
  travels with the result as extra information.
scene: fruit_bowl
turns:
  - point: [3]
  - user: "could you put this into the bowl?"
    expect_call: "insert #banana, bowl"
    expect_grounded: 3
    expect_state: resolved
