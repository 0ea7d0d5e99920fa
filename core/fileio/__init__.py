"""Files on disk: writes that a crash cannot leave half done, and validation errors of files
described for people (file, field, the fix).

May import: robobasis.core.errors and robobasis.schemas only.
"""
