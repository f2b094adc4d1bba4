name: "no pointing gesture, a named object on the table"
description: >
  p = no with a noun the scene contains: still a plain call, no `#` (nothing was pointed
  at); the robot sees exactly one knife, so the call acts on it (the Turn grounds it).
scene: kitchen_table
turns:
  - point: none
  - user: "could you wash the knife?"
    expect_call: "wash knife"
    expect_grounded: 7
    expect_state: resolved
