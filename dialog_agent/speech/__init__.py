"""Offline speech in and out (issue 23): pocketsphinx recognition with a domain language
model built from the NLU data generator, espeak-ng synthesis, WAV reading and a microphone
stream cut into utterances by pocketsphinx's Endpointer.

Modules: `errors` (the one-line errors), `audio` (WAV in any rate/channels -> 16 kHz mono),
`espeak` (ctypes binding of the libespeak-ng that the espeakng-loader wheel bundles),
`pronounce` (espeak phonemes -> CMU phones for words the dictionary lacks), `domain_lm`
(corpus, ARPA model and dictionary, built once and cached), `asr` (the recognizer),
`tts` (the robot's voice), `mic` (listening), `wer` (word error rate).
"""
