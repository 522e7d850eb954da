"""lark, imported without the third-party `regex` module.

lark imports `regex` whenever it is installed, which costs about 10 ms at every start of the
command line, though only lark's `regex=True` option uses it; both our grammars (HATP's and
HDDL's) need only `re`. So lark is imported once here with `regex` hidden, and the module is
visible again afterwards to anything else that wants it.
"""
import sys

_hidden = "regex" not in sys.modules
if _hidden:
    sys.modules["regex"] = None          # `import regex` now raises ImportError
try:
    import lark
    import lark.exceptions
    import lark.lexer
finally:
    if _hidden:
        del sys.modules["regex"]

Lark, Token, Tree, Transformer = lark.Lark, lark.Token, lark.Tree, lark.Transformer
UnexpectedCharacters = lark.exceptions.UnexpectedCharacters
UnexpectedEOF = lark.exceptions.UnexpectedEOF
UnexpectedInput = lark.exceptions.UnexpectedInput
UnexpectedToken = lark.exceptions.UnexpectedToken
PatternStr = lark.lexer.PatternStr
