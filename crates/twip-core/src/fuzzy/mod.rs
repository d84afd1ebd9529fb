//! Mamdani fuzzy inference (paper section 3, Table 1). Under construction.
