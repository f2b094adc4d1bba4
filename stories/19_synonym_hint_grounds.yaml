name: a synonym of the label grounds the call ("mug" names a cup)
description: >
  The user says "mug"; the candidate is a COCO "cup": the hint names it, the call is
  grounded with the candidate's label.
scene: kitchen_table
turns:
  - point: [1, 3]
  - user: "could you fetch me that mug?"
    expect_call: "carry #cup"
    expect_grounded: 3
    expect_state: resolved
