name: a size or an ordinal said in the request picks one candidate
description: >
  Among several bowls the request asks for the largest one; among two cups for the first
  one (counted from the left). Both are read by the attribute clarifier.
scene: three_bowls
turns:
  - point: [1, 2, 3]
  - user: "please give me the largest bowl"
    expect_call: "carry #bowl"
    expect_grounded: 2
    expect_state: resolved
  - point: [1, 3]
    after: 5.0
  - user: "get me the first bowl"
    expect_call: "carry #bowl"
    expect_grounded: 1
    expect_state: resolved
