#pragma once
// The program's commands (run, ...), behind a thin main.
namespace imd {
int app_main(int argc, char** argv);
}
