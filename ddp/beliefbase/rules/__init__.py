"""ASP files of the domain-independent belief-update policy (package data)."""
