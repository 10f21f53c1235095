"""The Processing provider ``sarstereo`` and its algorithms (parameter mapping only)."""
