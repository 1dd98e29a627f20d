// Must not compile: a handle to a property the table does not declare.
#include <usph/sdk.hpp>
constexpr usph_property_desc properties[] = {usph::sdk::real_property("drag", "d", "1/s", 1.0, 0.0, 10.0)};
constexpr auto typo = usph::sdk::scalar_handle(properties, "darg");
int main() { return int(typo.index); }
