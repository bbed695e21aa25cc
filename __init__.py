"""groundplan: grounding natural-language instructions to plans."""

__version__ = "0.1.0"
