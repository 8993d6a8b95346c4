#include <catch2/catch.hpp>
#include <flexgait/flexgait.hpp>

#include <cstdio>
#include <fstream>

using namespace flexgait;

TEST_CASE("defaults are the paper's table 1", "[parameters]") {
  const Parameters p;
  CHECK(p.mass_hat == 40.548);
  CHECK(p.mass_thigh == 6.882);
  CHECK(p.mass_shank == 3.162);
  CHECK(p.mass_foot == 0.682);
  CHECK(p.length_foot == 0.122);
  CHECK(p.length_shank == 0.379);
  CHECK(p.length_thigh == 0.420);
  CHECK(p.length_hat == 0.536);
  CHECK(p.com_foot == 0.050);
  CHECK(p.com_shank == 0.154);
  CHECK(p.com_thigh == 0.200);
  CHECK(p.com_hat == 0.332);
  CHECK(p.inertia_foot == 0.00014);
  CHECK(p.inertia_shank == 0.03001);
  CHECK(p.inertia_thigh == 0.09485);
  CHECK(p.inertia_hat == 1.09933);
  CHECK(p.gravity == 9.8);
  const Model m(p);
  // Table 1 masses sum to 62.0 kg (the paper's table 1).
  CHECK(m.total_mass() == Approx(62.0).epsilon(1e-12));
}

TEST_CASE("parameters by name, with a clear error for unknown names", "[parameters]") {
  Parameters p;
  p.set("mass_hat", 50.0);
  CHECK(p.mass_hat == 50.0);
  CHECK(p.get("mass_hat") == 50.0);
  CHECK(parameter_info().size() == 24);
  CHECK(parameter_info()[1].name == "mass_hat");
  try {
    p.set("mass_haat", 1.0);
    FAIL("no throw");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    CHECK(msg.find("unknown parameter 'mass_haat'") != std::string::npos);
    CHECK(msg.find("did you mean 'mass_hat'") != std::string::npos);
  }
}

TEST_CASE("parameters from JSON", "[parameters]") {
  const Parameters p = parameters_from_json(R"({"mass_hat": 45.0, "contact_damping": 2})");
  CHECK(p.mass_hat == 45.0);
  CHECK(p.contact_damping == 2.0);
  CHECK(p.mass_thigh == 6.882);  // untouched keys keep defaults

  // Round trip of every value through text.
  Parameters q;
  q.mass_foot = 0.7;
  q.friction_velocity = 0.02;
  const Parameters r = parameters_from_json(parameters_to_json(q));
  for (const auto& info : parameter_info()) CHECK(r.get(info.name) == q.get(info.name));

  CHECK_THROWS_WITH(parameters_from_json(R"({"mass_hat": -1})"), Catch::Contains("'mass_hat' must be finite and > 0"));
  CHECK_THROWS_WITH(parameters_from_json(R"({"lenght_foot": 0.1})"),
                    Catch::Contains("unknown parameter 'lenght_foot'") && Catch::Contains("length_foot"));
  CHECK_THROWS_WITH(parameters_from_json(R"({"mass_hat": "heavy"})"), Catch::Contains("must be a number"));
  CHECK_THROWS_WITH(parameters_from_json(R"([1, 2])"), Catch::Contains("expected a JSON object"));
  CHECK_THROWS_WITH(parameters_from_json(R"({"mass_hat": )"), Catch::Contains("not valid JSON"));
  CHECK_THROWS_WITH(parameters_from_json(R"({"com_shank": 0.5})"), Catch::Contains("com_shank") && Catch::Contains("<= length_shank"));
}

TEST_CASE("parameter files", "[parameters]") {
  const std::string path = "flexgait_test_params.json";
  {
    std::ofstream out(path);
    out << R"({"mass_thigh": 7.5, "foot_height": 0.07})";
  }
  const Parameters p = load_parameters(path);
  CHECK(p.mass_thigh == 7.5);
  CHECK(p.foot_height == 0.07);
  std::remove(path.c_str());
  CHECK_THROWS_WITH(load_parameters("no/such/file.json"), Catch::Contains("cannot open parameter file 'no/such/file.json'"));
}
