# The words by which the dialog reads the structure of an utterance before the NLU sees it
# (dialog_agent/dialog/utterance_parts.py, DESIGN §5.4). The NLU reads one request at a time;
# these lists find the parts: small talk, the reason for a request, coordinated requests.

# Small talk: an utterance made only of these phrases (and the fillers) asks for nothing;
# it gets the short reply of prompts/dialog.yaml `social.<kind>` and changes no state.
social:
  thanks: ["thanks", "thank you", "thankyou", "thx", "ty", "cheers", "ta", "much appreciated",
           "appreciate it", "i appreciate it", "many thanks", "thanks a lot", "thanks a bunch"]
  greeting: ["hello", "hi", "hey", "hiya", "howdy", "good morning", "good afternoon",
             "good evening", "morning", "greetings", "yo"]
  praise: ["good job", "great job", "nice job", "well done", "nice work", "good work",
           "great work", "perfect", "great", "awesome", "excellent", "nice", "cool",
           "good robot", "brilliant", "amazing", "nicely done", "good", "wonderful"]
  farewell: ["bye", "goodbye", "good bye", "bye bye", "see you", "see you later",
             "good night", "later"]
social_fillers: ["robot", "very", "much", "so", "a", "lot", "you", "there", "again", "buddy",
                 "friend", "mate", "oh", "wow", "that's", "that", "is", "was", "really",
                 "indeed", "man", "everyone", "all"]

# A reason for the request ("pass me the scissors, I need to cut some paper") is no request:
# a clause that starts with one of these is set aside before the NLU reads the request.
# Clauses are separated by commas, ";", " - " and the subordinators below.
reason_starts: ["i need to", "i want to", "i'd like to", "i would like to", "i have to",
                "i've got to", "i got to", "i gotta", "i wanna", "i'm going to", "i am going to",
                "i'm gonna", "i am gonna", "i'm trying to", "i am trying to", "i'm about to",
                "i am about to", "we need to", "we want to", "we have to", "i need it to",
                "i need it for", "i want it for", "i'm", "because", "so that", "so i can",
                "so we can", "so i could", "since", "as i", "in order to", "cause", "'cause"]
subordinators: ["because", "so that", "so i can", "so we can", "so i could", "since",
                "in order to", "cause"]
# A purpose after the request ("give me the sponge to wash the plate"): this word, then an
# action word and its object, after a clause that has its own action word, is a reason too.
purpose_words: ["to"]

# Coordination: "wash that knife and then put it away" (two actions: the word after the
# coordinator is an action word), "give me the fork and the knife" (two objects of one verb).
coordinators: ["and then", "and after that", "and afterwards", "then", "and also", "and", "after that"]
# Where an object phrase begins and ends, for two coordinated objects.
determiners: ["the", "a", "an", "this", "that", "these", "those", "my", "your", "some", "his",
              "her", "our", "their"]
prepositions: ["in", "into", "on", "onto", "to", "from", "with", "under", "inside", "next",
               "near", "at", "by", "behind", "over", "beside", "for", "out", "off", "away",
               "down", "up", "back", "please"]
# Words in a later part that refer to the object of the part before it ("put it away").
anaphora: ["it", "them"]
