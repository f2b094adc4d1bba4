"""Dialog stories: scripted conversations with expectations, the dialog test suites.

`loader.load_story(path)` reads and checks a YAML story, `runner.run_story(story, nlu)`
plays it against the dialog manager on a fake clock, `report` and `junit` show the results.
"""
