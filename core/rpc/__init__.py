"""Rational polynomial (RPC) sensor models: the model, its readers/writers and its fit."""

from .model import Rpc

__all__ = ["Rpc"]
