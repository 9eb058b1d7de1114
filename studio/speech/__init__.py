"""Speech: synthesis through pyttsx3/eSpeak NG, word and phoneme timings, visemes."""
