"""Edits as commands with do() and undo(), for the studio's undo stack and the composer."""

from studio.edit.base import Change, Command, Macro, merge_changes
from studio.edit.cast import (
    AddCharacter,
    AddProp,
    RemoveCharacter,
    RemoveProp,
    SetCharacterField,
    SetPropField,
)
from studio.edit.clips import (
    InsertClip,
    MoveClip,
    RemoveClip,
    ResizeClip,
    SetClipField,
    SetContentField,
)
from studio.edit.keys import MoveKey, RemoveKey, SetKey
from studio.edit.structure import (
    AddMotion,
    AddRelation,
    RemoveRelation,
    SetMeta,
    SetRegistration,
    SetSettings,
    SetTitle,
)

__all__ = [
    "AddCharacter",
    "AddMotion",
    "AddProp",
    "AddRelation",
    "Change",
    "Command",
    "InsertClip",
    "Macro",
    "MoveClip",
    "MoveKey",
    "RemoveCharacter",
    "RemoveClip",
    "RemoveKey",
    "RemoveProp",
    "RemoveRelation",
    "ResizeClip",
    "SetCharacterField",
    "SetClipField",
    "SetContentField",
    "SetKey",
    "SetMeta",
    "SetPropField",
    "SetRegistration",
    "SetSettings",
    "SetTitle",
    "merge_changes",
]
