// Must not compile: a vec3 property taken as a scalar.
#include <usph/sdk.hpp>
constexpr usph_property_desc properties[] = {
    usph::sdk::vec3_property("g", "gravity", "m/s^2", 0.0, -9.81, 0.0, -1e4, 1e4)};
constexpr auto g = usph::sdk::scalar_handle(properties, "g");
int main() { return int(g.index); }
