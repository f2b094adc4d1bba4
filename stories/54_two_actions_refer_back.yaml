name: two actions on one object, "it" in the second names the first's object
description: >
  "wash that knife and then put it away" while pointing at the knife: two calls in order,
  both grounded in the knife.
scene:
  name: cutlery
  pointed: [2]
turns:
  - user: "wash that knife and then put it away"
    expect_calls: ["wash #knife", "put #knife"]
    expect_grounded: 2
    expect_state: resolved
