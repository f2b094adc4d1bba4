name: the whole scene is context, not only what is pointed at
description: >
  With no gesture, "give me the banana" when the robot sees one banana acts on that banana
  (the call has no `#`: nothing was pointed at; the Turn grounds the banana). Pointing at a
  cup and a bottle, "give me the green one" grounds the one green object among them.
scene: kitchen_table
turns:
  - point: none
  - user: "give me the banana"
    expect_call: "carry banana"
    expect_grounded: 2
    expect_state: resolved
  - point: [3, 8]
    after: 5.0
  - user: "give me the green one"
    expect_call: "carry #bottle"
    expect_grounded: 8
    expect_state: resolved
