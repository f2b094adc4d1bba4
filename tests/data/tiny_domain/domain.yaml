# A tiny domain for the tests: three skills, four objects, twenty activities.
domain: tiny
about: a desk robot that fetches, charges and recycles
skills:
  carry:
    say: [give, hand, bring]
    second: [person, place]
  charge:
    say: [charge, recharge, plug in]
  recycle:
    say: [recycle, throw away]
objects:
  stapler: {synonyms: [staple gun], category: [gadget]}
  lamp: {synonyms: [desk lamp, light], category: [gadget]}
  phone: {synonyms: [mobile], category: [gadget]}
  crate: {synonyms: [box], container: true}
places: [shelf, mailroom]
activities: activities.txt
responses:
  which_one_class: "Which of the {A}s do you mean?"
