"""The bottom layer: the exception tree, value checks, array types, optional imports, file output.

Every other package may import from here; nothing here imports another afsmc package.
"""
