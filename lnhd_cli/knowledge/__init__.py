"""Knowledge: sensor logs, rule extraction (NFRB), inversion (IR -> DR) and fusion (UFRB)."""
