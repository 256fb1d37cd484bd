// Times the whole design (Controller I bisection + observer + verification) of the paper's
// vehicle, for each observer method. Usage: aftc-bench-design [repetitions]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "aftc/design/design.hpp"

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  for (aftc::ObserverMethod method : {aftc::ObserverMethod::Riccati, aftc::ObserverMethod::Lmi}) {
    aftc::VehicleConfig config;
    config.design.observer.method = method;
    std::vector<double> seconds;
    aftc::DesignResult last;
    for (int i = 0; i < reps; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      last = aftc::design(config);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(seconds.begin(), seconds.end());
    std::printf("design (observer %-7s): %d runs, min %.3f s, median %.3f s, max %.3f s; "
                "gamma_opt %.6f, observer norm %.4f, %d SB10FD calls\n",
                aftc::to_string(method), reps, seconds.front(), seconds[seconds.size() / 2],
                seconds.back(), last.gamma_opt, last.observer_norm_verified, last.sb10fd_calls);
  }
  return 0;
}
