"""Material test data: lab workbooks of shear-tester results, their reduction to design properties, and the store that keeps them.

- :mod:`silocheck.labdata.model`: what a workbook holds and what it reduces to (SI inside).
- :mod:`silocheck.labdata.workbook`: read a workbook (``docs/excel-format.md``), write the template.
- :mod:`silocheck.labdata.reduce`: yield loci, flow functions, wall friction, compressibility.
- :mod:`silocheck.labdata.store`: the user store (SQLite), versioned and transactional.
- :mod:`silocheck.labdata.source`: the store as the material source ``lab`` (a built-in plugin).
"""
