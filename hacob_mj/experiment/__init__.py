"""Running trials and the trial log they write."""
