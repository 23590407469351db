#pragma once
// Stop requests: SIGTERM and SIGINT set a flag that running seeds poll between steps; a seed that
// sees it checkpoints and the program exits 75 ("interrupted, resume me").
namespace imd {

void install_stop_handlers();
bool stop_requested();
int stop_signal();              // the signal that asked (0: none)
void request_stop(int signal);  // for tests and for the handlers
// Wall seconds since the stop was asked for (-1: it was not): how long a seed took to notice it.
double seconds_since_stop_request();

}  // namespace imd
