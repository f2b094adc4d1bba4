"""The compact T5 trained from scratch (see model_card.json): `--model scratch`, the baseline and the model that needs no pretrained weights; `load_nlu("scratch")` reads it."""
