"""The gait_dyn exception hierarchy. Every error raised by the Rust library arrives as one of
these, with the Rust message (which names the file, line, joint, frame or argument at fault)."""


class Error(Exception):
    """Base class of every gait_dyn error. Also raised, with "internal error" in the message,
    if the Rust library panics (a bug: please report it)."""


class InputError(Error, ValueError):
    """An argument is wrong: an array of the wrong shape or length, a NaN or inf entry, an
    unknown joint, frame or link name, an option out of range."""


class ModelError(Error, ValueError):
    """A model cannot be built or used: malformed or non-physical URDF (the message gives the
    line and column), an unsupported joint type, a singular articulated inertia, a forward study
    that cannot be integrated on the model."""


class FileError(Error, OSError):
    """A file cannot be read or written (missing, unreadable, a directory...)."""


class FormatError(Error, ValueError):
    """A data file's content is malformed: a motion table's header, a field that is not a
    number, rows of different lengths."""


__all__ = ["Error", "InputError", "ModelError", "FileError", "FormatError"]

for _cls in (Error, InputError, ModelError, FileError, FormatError):
    _cls.__module__ = "gait_dyn"  # shown in tracebacks as gait_dyn.InputError
