// Process-wide HDF5 settings of the writers (h5_handle.hpp).
//
// HDF5 1.10 closes every file still open when the process exits (H5_term_library, an atexit
// handler). A file whose H5Fclose failed (its last metadata could not be written: a full disk)
// stays half-closed, and that second close crashes the process (SIGSEGV in H5F__close_cb) after
// the run has reported its failure. H5dont_atexit(), which must come before the library's first
// use, leaves such files to the kernel: every writer closes its files itself, so a run that ends
// normally has none open at exit.
#include <hdf5.h>

#include "h5_handle.hpp"

namespace sph::io::detail {
namespace {

// Runs during static initialisation, before main() and before any HDF5 call of this program
// (this file is linked wherever a writer is: every writer calls silence_hdf5_errors()).
const bool g_hdf5_exit_handler_off = H5dont_atexit() >= 0;

}  // namespace

void silence_hdf5_errors() {
  (void)g_hdf5_exit_handler_off;
  (void)H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

}  // namespace sph::io::detail
