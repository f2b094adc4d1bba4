# Words that refer to the pointed object without naming its kind (DESIGN §3: generic
# phrases and categories are not hints). If the NLU writes one of them as a hint
# (`carry #fruit`), the decision treats the slot as a generic `#`.
generic:
  - thing
  - things
  - object
  - objects
  - item
  - items
  - one
  - stuff
  - something
  - it
  - this
  - that
  - fruit
  - vegetable
  - veggie
  - utensil
  - piece of cutlery
  - drink
  - beverage
  - container
  - food
  - snack
  - dessert
  - device
  - gadget
  - toy
  - tool
  - kitchen tool
