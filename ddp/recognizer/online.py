class OnlineRecognizer:  # placeholder
    pass
