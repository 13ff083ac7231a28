// Moved: the all-or-nothing output files are in the io layer now.
#include "sidcar/output_file.h"
