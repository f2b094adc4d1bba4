# The seven clarification responses of DESIGN §3, exactly worded.
# Placeholders: {X} the object hint as the user said it, {X_plural} its plural,
# {A} the single candidate label, {a_A} that label with its article ("an apple"),
# {list} the counted list of candidate labels ("a cup and two bowls" -> "a cup and bowls").
# The keys are stable identifiers used in datasets, metrics and logs.
responses:
  cannot_see_hint: "I cannot see the {X}. Please point exactly to it."
  cannot_see_anything: "I cannot see anything. Please point exactly to the object you refer to."
  cannot_see_hint_but_one: "I cannot see the {X}, but I see {a_A}. Please point exactly to the {X}."
  only_see_list: "I only see {list}. Please point exactly to the {X}."
  multiple_hint: "I see multiple {X_plural}. Which {X} do you mean?"
  which_one_class: "Which {A} do you mean?"
  point_or_describe: "Please point exactly to the object you refer to or describe it."
