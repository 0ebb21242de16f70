"""Small stand-alone tools on run directories (check_snapshot_h5py)."""
