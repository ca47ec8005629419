"""Output: the paper's figures (matplotlib), pyvista sections, the stability table and the report text.
Takes computed numbers; imports the theory for reference curves, never a study."""
