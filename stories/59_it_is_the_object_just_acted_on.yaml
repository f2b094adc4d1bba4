name: "\"it\" in the second action is the very object the first acted on"
description: >
  Pointing at two cups, "wash the green cup and then put it in the sink": the first call
  grounds the green cup, and "it" is that cup, not "a cup" to ask about again.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "wash the green cup and then put it in the sink"
    expect_calls: ["wash #cup", "insert #cup, sink"]
    expect_grounded: 4
    expect_state: resolved
