name: "no pointing gesture, a named object on the table"
description: >
  p = no with a noun the scene contains: still a plain call, no `#`, no grounding.
scene: kitchen_table
turns:
  - point: none
  - user: "could you wash the knife?"
    expect_call: "wash knife"
    expect_grounded: none
    expect_state: resolved
