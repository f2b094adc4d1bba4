# Nouns the attribute clarifier reads as "one of these COCO labels" in a clarification ("the
# fruit", "the utensil", "the mug"): a group of labels, or a label the lexicon does not know
# (yet). A word the lexicon resolves itself (coco_synonyms.yaml) takes the lexicon's label.
# Plurals are listed where they are meant: a word is matched as written.
categories:
  fruit: [apple, banana, orange]
  fruits: [apple, banana, orange]
  cutlery: [fork, knife, spoon]
  utensil: [fork, knife, spoon]
  utensils: [fork, knife, spoon]
  mug: [cup]
  mugs: [cup]
  phone: [cell phone]
  phones: [cell phone]
  mobile: [cell phone]
  smartphone: [cell phone]
  glass: [wine glass, cup]
  glasses: [wine glass, cup]
  computer: [laptop]
  notebook: [laptop, book]
  plate: [bowl]
  dish: [bowl]
