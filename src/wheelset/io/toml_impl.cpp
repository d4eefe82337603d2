// toml++'s implementation, compiled once into the library: with TOML_HEADER_ONLY=0 (a public definition of the
// library) every other unit sees the declarations only, and this one defines them (toml++'s documented
// single-unit mode), so that the tool does not load Debian's shared libtomlplusplus at every start.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
