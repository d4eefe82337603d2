// Runs a case with the installed library: `downstream CASE` prints the termination and the largest L/V.
#include <cstdio>
#include <exception>

#include "wheelset/core/error.hpp"
#include "wheelset/io/case_file.hpp"
#include "wheelset/io/run_case.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: downstream CASE\n");
    return 2;
  }
  try {
    const wheelset::io::Case c = wheelset::io::read_case(argv[1], {"simulation.end_time=0.5"});
    const wheelset::io::RunRecord r = wheelset::io::run_case(c, false);
    std::printf("%s %.6f\n", r.summary["termination"].get<std::string>().c_str(),
                r.summary["max_LV"]["left"].get<double>());
  } catch (const wheelset::InputError& e) {
    std::fprintf(stderr, "downstream: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "downstream: %s\n", e.what());
    return 1;
  }
  return 0;
}
