"""Every matplotlib call: the figures of models, runs, reproductions and the peers benchmark."""
