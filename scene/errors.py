"""Errors a user can cause and fix; the command line prints them as one line and exits 2."""


class UserError(Exception):
    """Base of every error that is the user's input or the machine's set-up, not a bug."""


class SceneError(UserError):
    """A scene file that cannot be loaded: names the file and the offending key."""

    def __init__(self, source: str, key: str, message: str):
        self.source = source
        self.key = key
        self.message = message
        super().__init__(f"{source}: {key}: {message}")
