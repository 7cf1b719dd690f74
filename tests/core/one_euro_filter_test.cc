// The 1€ filter (Casiez, Roussel & Vogel, CHI 2012) against two test vectors computed with the
// reference implementation (casiez/OneEuroFilter, python/OneEuroFilter/OneEuroFilter.py), its
// rejections and its real-time contract.
#include "core/filter/one_euro_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "tests/support/allocation_counter.h"

namespace teleop {
namespace {

constexpr double kTol = 1e-12;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct SineRow {
  double x;          // the input x_i
  double x_hat;      // the paper / reference filter
  double x_hat_raw;  // the raw-derivative variant (derivative against the previous raw sample)
};

// test vector 1 (the reference OneEuroFilter.py's outputs): noisy sine, 100 Hz, 50 samples (i in
// the comments)
constexpr SineRow kSine[] = {
    {-0.004285714285714, -0.004285714285714, -0.004285714285714},  // 0
    {0.038553616220985, -0.001748940752341, -0.001748940752341},   // 1
    {0.081361948100742, 0.003187961752643, 0.003180255642450},     // 2
    {0.082679741889943, 0.007923083690815, 0.007894606819740},     // 3
    {0.125333233564304, 0.014945476282188, 0.014869018436783},     // 4
    {0.167863036468802, 0.024139060522275, 0.023967506816322},     // 5
    {0.168809886014296, 0.032876326846822, 0.032578521713743},     // 6
    {0.211000384253685, 0.043693357790013, 0.043199665164727},     // 7
    {0.252975601450569, 0.056483099354419, 0.055702418289082},     // 8
    {0.294705391753515, 0.071143426530290, 0.069963227448689},     // 9
    {0.294731280089233, 0.084985641337621, 0.083367370849146},     // 10
    {0.335880777388149, 0.100621136057454, 0.098442281605373},     // 11
    {0.376695981256106, 0.117947914815270, 0.115070412958371},     // 12
    {0.417147890634781, 0.136866246512164, 0.133138866395724},     // 13
    {0.415779291565073, 0.154611784193146, 0.150032192486664},     // 14
    {0.455419071168118, 0.173876793483546, 0.168301123486789},     // 15
    {0.494610816958858, 0.194559312168132, 0.187837509287408},     // 16
    {0.491898558607514, 0.213840552755548, 0.206026427625212},     // 17
    {0.530112509264711, 0.234470445174715, 0.225428255526808},     // 18
    {0.567797663566416, 0.256345563609380, 0.245939143093001},     // 19
    {0.604928109435330, 0.279364398552619, 0.267459537012220},     // 20
    {0.600049910795833, 0.300644057306920, 0.287377377577968},     // 21
    {0.635995418320118, 0.323009328411417, 0.308268015482214},     // 22
    {0.671311865323652, 0.346358345412412, 0.330035269011022},     // 23
    {0.664547105928689, 0.367770040079715, 0.350070007989783},     // 24
    {0.698535352615119, 0.390117021191865, 0.370951719795626},     // 25
    {0.731825770278554, 0.413298246401315, 0.392587415670507},     // 26
    {0.764396783916174, 0.437215591150936, 0.414888184829562},     // 27
    {0.754798957061504, 0.458910124113182, 0.435250910735620},     // 28
    {0.785869298089976, 0.481310424814067, 0.456263786914538},     // 29
    {0.816159851517805, 0.504320143153764, 0.477840438613637},     // 30
    {0.845652002845990, 0.527846303997824, 0.499898426820499},     // 31
    {0.832899354073444, 0.548906694952146, 0.519842243835847},     // 32
    {0.860742027003944, 0.570473486815788, 0.540265362866093},     // 33
    {0.887735251472435, 0.592455974957921, 0.561087389770277},     // 34
    {0.872435095616939, 0.611865246129173, 0.579719011108640},     // 35
    {0.897684195323162, 0.631692748824756, 0.598751478347657},     // 36
    {0.922040339969695, 0.651850165904027, 0.618106575535909},     // 37
    {0.945490771602537, 0.672253371411464, 0.637709959052583},     // 38
    {0.926595054668511, 0.689917435574424, 0.654982521214927},     // 39
    {0.948199373438011, 0.707849310092111, 0.672516983234352},     // 40
    {0.968865114248372, 0.725967042947708, 0.690240817266093},     // 41
    {0.988583161128631, 0.744193067015801, 0.708085278869726},     // 42
    {0.965916761938747, 0.759558449187145, 0.723482689190678},     // 43
    {0.983715822157260, 0.775072177926195, 0.739024923728968},     // 44
    {1.000545483452281, 0.790658427792128, 0.754644790175314},     // 45
    {0.974971844171621, 0.803368056547213, 0.767783396439937},     // 46
    {0.989847678888794, 0.816198097932017, 0.781026437264684},     // 47
    {1.003741014142557, 0.829074331359610, 0.794308548304162},     // 48
    {1.016649417508589, 0.841927405228532, 0.807568140547047},     // 49
};
constexpr int kSineCount = sizeof(kSine) / sizeof(kSine[0]);

// its parameters: freq = 100 (no timestamps), mincutoff 1.0, beta 0.007, dcutoff 1.0
const OneEuroParams kSineParams{1.0, 0.007, 1.0};
constexpr double kSineRateHz = 100.0;

// its input, defined here
double SineInput(int i) {
  const double t = i / 100.0;
  const double noise = 0.02 * (double((37 * i + 11) % 29) / 14.0 - 1.0);
  return std::sin(2.0 * M_PI * 0.5 * t) + noise;
}

TEST(OneEuroFilterTest, SineInputIsReproducedExactly) {
  ASSERT_EQ(kSineCount, 50);
  for (int i = 0; i < kSineCount; ++i) EXPECT_NEAR(SineInput(i), kSine[i].x, kTol) << "i = " << i;
}

TEST(OneEuroFilterTest, SineMatchesThePaperColumn) {
  OneEuroFilter filter(kSineParams, kSineRateHz);
  for (int i = 0; i < kSineCount; ++i) {
    double x_hat = 0.0;
    ASSERT_TRUE(filter.Filter(SineInput(i), &x_hat).ok());
    EXPECT_NEAR(x_hat, kSine[i].x_hat, kTol) << "i = " << i;
    EXPECT_EQ(x_hat, filter.value());
  }
}

TEST(OneEuroFilterTest, SineIntermediateValuesOfRowsZeroToThree) {
  // the reference implementation's intermediate values (the paper's variant): (dx, dx̂, fc, α)
  const double expected[4][4] = {
      {0, 0, 1, 0.0591173974417489},
      {4.28393305066997, 0.253254972770301, 1.00177278480939, 0.0592159938861964},
      {8.31108888530827, 0.729613142697411, 1.00510729199888, 0.0594013922015804},
      {7.94917801372998, 1.15641502853473, 1.00809490519974, 0.059567441186921},
  };
  OneEuroFilter filter(kSineParams, kSineRateHz);
  for (int i = 0; i < 4; ++i) {
    double x_hat = 0.0;
    ASSERT_TRUE(filter.Filter(SineInput(i), &x_hat).ok());
    EXPECT_NEAR(filter.instantaneous_derivative(), expected[i][0], kTol) << "dx, i = " << i;
    EXPECT_NEAR(filter.derivative(), expected[i][1], kTol) << "dx_hat, i = " << i;
    EXPECT_NEAR(filter.cutoff_hz(), expected[i][2], kTol) << "fc, i = " << i;
    EXPECT_NEAR(filter.alpha(), expected[i][3], kTol) << "alpha, i = " << i;
  }
}

TEST(OneEuroFilterTest, TheRawDerivativeVariantIsDetected) {
  // the raw-derivative column really is that variant: a few lines of it reproduce the column
  const double te = 1.0 / kSineRateHz;
  const auto alpha = [te](double fc) { return 1.0 / (1.0 + 1.0 / (2.0 * M_PI * fc) / te); };
  double x_prev = SineInput(0), x_hat_raw = x_prev, dx_hat_raw = 0.0;
  for (int i = 1; i < kSineCount; ++i) {
    const double x = SineInput(i);
    dx_hat_raw += alpha(1.0) * ((x - x_prev) / te - dx_hat_raw);
    x_hat_raw += alpha(1.0 + 0.007 * std::abs(dx_hat_raw)) * (x - x_hat_raw);
    x_prev = x;
    ASSERT_NEAR(x_hat_raw, kSine[i].x_hat_raw, kTol) << "i = " << i;
  }
  // and the filter under test is not it: from row 2 on the columns part by more than 1e-6
  OneEuroFilter filter(kSineParams, kSineRateHz);
  for (int i = 0; i < kSineCount; ++i) {
    double x_hat = 0.0;
    filter.Filter(SineInput(i), &x_hat);
    if (i == 2) {
      EXPECT_GT(std::abs(x_hat - 0.003180255642450), 1e-6);
    }
    if (i >= 2) {
      EXPECT_GT(std::abs(x_hat - kSine[i].x_hat_raw), 1e-6) << "i = " << i;
    }
  }
}

TEST(OneEuroFilterTest, TimestampsEveryHundredthOfASecondGiveTheSameOutput) {
  OneEuroFilter fixed(kSineParams, kSineRateHz);
  OneEuroFilter stamped(kSineParams);
  EXPECT_EQ(stamped.rate_hz(), 0.0);
  for (int i = 0; i < kSineCount; ++i) {
    double a = 0.0, b = 0.0;
    ASSERT_TRUE(fixed.Filter(SineInput(i), &a).ok());
    ASSERT_TRUE(stamped.Filter(i / 100.0, SineInput(i), &b).ok());
    EXPECT_NEAR(b, a, kTol) << "i = " << i;
    EXPECT_NEAR(b, kSine[i].x_hat, kTol) << "i = " << i;
  }
}

TEST(OneEuroFilterTest, StepWithStrongBetaMatchesTheReference) {
  struct StepRow {
    double x, dx_hat, fc, x_hat;
  };
  // test vector 2 (the reference OneEuroFilter.py's outputs): unit step at i = 3, 100 Hz, beta 0.5
  constexpr StepRow kStep[] = {
      {0, 0.000000000000000, 1.000000000000000, 0.000000000000000},   // 0
      {0, 0.000000000000000, 1.000000000000000, 0.000000000000000},   // 1
      {0, 0.000000000000000, 1.000000000000000, 0.000000000000000},   // 2
      {1, 5.911739744174894, 3.955869872087447, 0.199073895279656},   // 3
      {1, 10.297119761568762, 6.148559880784381, 0.422266880238611},  // 4
      {1, 13.103788685738369, 7.551894342869184, 0.608183581218950},  // 5
      {1, 14.645443497339089, 8.322721748669544, 0.742722320468182},  // 6
      {1, 15.300601676773557, 8.650300838386778, 0.833316958809122},  // 7
      {1, 15.381456685637898, 8.690728342818950, 0.892188125295400},  // 8
      {1, 15.109500742105183, 8.554750371052592, 0.929878948872565},  // 9
      {1, 14.630803786441131, 8.315401893220566, 0.953942636671355},  // 10
      {1, 14.038147889407700, 8.019073944703850, 0.969373765334828},  // 11
  };
  OneEuroFilter filter(OneEuroParams{1.0, 0.5, 1.0}, 100.0);
  for (int i = 0; i < 12; ++i) {
    double x_hat = -1.0;
    ASSERT_TRUE(filter.Filter(kStep[i].x, &x_hat).ok());
    EXPECT_NEAR(filter.derivative(), kStep[i].dx_hat, kTol) << "i = " << i;
    EXPECT_NEAR(filter.cutoff_hz(), kStep[i].fc, kTol) << "i = " << i;
    EXPECT_NEAR(x_hat, kStep[i].x_hat, kTol) << "i = " << i;
  }
}

TEST(OneEuroFilterTest, ConstantInputPassesThroughExactly) {
  for (const double c : {0.37, -123.456, 1e-9, 0.0}) {
    OneEuroFilter fixed(OneEuroParams{0.5, 0.2, 2.0}, 1000.0);
    OneEuroFilter stamped(OneEuroParams{0.5, 0.2, 2.0});
    for (int i = 0; i < 1000; ++i) {
      double a = 0.0, b = 0.0;
      ASSERT_TRUE(fixed.Filter(c, &a).ok());
      ASSERT_TRUE(stamped.Filter(0.25 + 0.001 * i, c, &b).ok());
      ASSERT_EQ(a, c);
      ASSERT_EQ(b, c);
    }
    EXPECT_EQ(fixed.derivative(), 0.0);
    EXPECT_EQ(stamped.cutoff_hz(), 0.5);
  }
}

TEST(OneEuroFilterTest, TheFirstTimestampedSampleInitialises) {
  OneEuroFilter filter;
  double x_hat = 0.0;
  ASSERT_TRUE(filter.Filter(3.0, 0.8, &x_hat).ok());
  EXPECT_EQ(x_hat, 0.8);
  EXPECT_EQ(filter.derivative(), 0.0);
  EXPECT_EQ(filter.cutoff_hz(), 1.0);
  EXPECT_EQ(filter.alpha(), 1.0);
}

// feeds (bad_t, bad_x) after the sine's first 10 samples and checks that it changed nothing
void ExpectRejectedWithoutTrace(OneEuroFilter* filter, double bad_t, double bad_x,
                                StatusCode expected) {
  OneEuroFilter clean(kSineParams);
  double x_hat = 0.0, x_hat_clean = 0.0;
  for (int i = 0; i < 10; ++i) {
    filter->Filter(i / 100.0, SineInput(i), &x_hat);
    clean.Filter(i / 100.0, SineInput(i), &x_hat_clean);
  }
  const double last = x_hat;
  double out = 42.0;
  const Status status = filter->Filter(bad_t, bad_x, &out);
  EXPECT_EQ(status.code, expected) << status.detail;
  EXPECT_STRNE(status.detail, "");
  EXPECT_EQ(out, last);
  EXPECT_EQ(filter->value(), last);
  // the rejected sample left no trace: the rest of the signal filters as if it never came
  for (int i = 10; i < kSineCount; ++i) {
    ASSERT_TRUE(filter->Filter(i / 100.0, SineInput(i), &x_hat).ok());
    clean.Filter(i / 100.0, SineInput(i), &x_hat_clean);
    ASSERT_EQ(x_hat, x_hat_clean) << "i = " << i;
  }
}

TEST(OneEuroFilterTest, NonFiniteInputIsRejectedAndTheLastValueKept) {
  for (const double bad : {kNan, kInf, -kInf}) {
    OneEuroFilter filter(kSineParams);
    ExpectRejectedWithoutTrace(&filter, 0.095, bad, StatusCode::kNonFiniteInput);
    OneEuroFilter filter_t(kSineParams);
    ExpectRejectedWithoutTrace(&filter_t, bad, 0.5, StatusCode::kNonFiniteInput);
  }
  OneEuroFilter fixed(kSineParams, kSineRateHz);
  double out = 0.0;
  fixed.Filter(0.25, &out);
  out = 7.0;
  EXPECT_EQ(fixed.Filter(kNan, &out).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(out, 0.25);
}

TEST(OneEuroFilterTest, NonIncreasingTimestampIsRejected) {
  OneEuroFilter same(kSineParams);
  ExpectRejectedWithoutTrace(&same, 0.09, 0.5, StatusCode::kStaleInput);  // equal to the last
  OneEuroFilter older(kSineParams);
  ExpectRejectedWithoutTrace(&older, 0.05, 0.5, StatusCode::kStaleInput);
}

TEST(OneEuroFilterTest, ARejectedFirstSampleLeavesTheOutputAlone) {
  OneEuroFilter filter;
  double out = 5.0;
  EXPECT_EQ(filter.Filter(0.0, kNan, &out).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(out, 5.0);
  EXPECT_FALSE(filter.initialized());
  ASSERT_TRUE(filter.Filter(0.0, 1.5, &out).ok());
  EXPECT_EQ(out, 1.5);
}

TEST(OneEuroFilterTest, TheCallMustMatchTheTimeSource) {
  OneEuroFilter stamped;
  OneEuroFilter fixed(OneEuroParams{}, 100.0);
  double out = 3.0;
  EXPECT_EQ(stamped.Filter(1.0, &out).code, StatusCode::kFailed);
  EXPECT_EQ(fixed.Filter(0.0, 1.0, &out).code, StatusCode::kFailed);
  EXPECT_EQ(out, 3.0);
  EXPECT_FALSE(stamped.initialized());
  EXPECT_FALSE(fixed.initialized());
}

TEST(OneEuroFilterTest, OverflowIsRejected) {
  OneEuroFilter filter;
  double out = 0.0;
  ASSERT_TRUE(filter.Filter(0.0, -1e308, &out).ok());
  EXPECT_EQ(filter.Filter(1.0, 1e308, &out).code, StatusCode::kFailed);  // x − x̂ overflows
  EXPECT_EQ(out, -1e308);
}

TEST(OneEuroFilterTest, ResetStartsOver) {
  OneEuroFilter filter(kSineParams);
  double out = 0.0;
  for (int i = 0; i < 20; ++i) filter.Filter(i / 100.0, SineInput(i), &out);
  filter.Reset();
  EXPECT_FALSE(filter.initialized());
  // an earlier time is fine after a reset, and the first sample passes through again
  ASSERT_TRUE(filter.Filter(0.0, SineInput(0), &out).ok());
  EXPECT_EQ(out, SineInput(0));
  for (int i = 1; i < kSineCount; ++i) {
    ASSERT_TRUE(filter.Filter(i / 100.0, SineInput(i), &out).ok());
    EXPECT_NEAR(out, kSine[i].x_hat, kTol);
  }
}

TEST(OneEuroFilterTest, ValidateNamesTheFieldAndTheRange) {
  EXPECT_EQ(OneEuroParams{}.Validate(), "");
  EXPECT_EQ((OneEuroParams{1.0, 0.0, 1.0}.Validate()), "");  // beta = 0 is a plain low-pass
  EXPECT_EQ((OneEuroParams{0.0, 0.1, 1.0}.Validate()),
            "min_cutoff_hz must be finite and > 0 Hz, got 0");
  EXPECT_EQ((OneEuroParams{kInf, 0.1, 1.0}.Validate()),
            "min_cutoff_hz must be finite and > 0 Hz, got inf");
  EXPECT_EQ((OneEuroParams{1.0, -0.5, 1.0}.Validate()), "beta must be finite and >= 0, got -0.5");
  EXPECT_EQ((OneEuroParams{1.0, kNan, 1.0}.Validate()), "beta must be finite and >= 0, got nan");
  EXPECT_EQ((OneEuroParams{1.0, 0.1, -2.0}.Validate()),
            "d_cutoff_hz must be finite and > 0 Hz, got -2");
  OneEuroParams3 vector_params;
  EXPECT_EQ(vector_params.Validate(), "");
  vector_params.axis.beta = -1.0;
  EXPECT_EQ(vector_params.Validate(), "axis.beta must be finite and >= 0, got -1");

  EXPECT_THROW(OneEuroFilter(OneEuroParams{0.0, 0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(OneEuroFilter(OneEuroParams{}, 0.0), std::invalid_argument);
  EXPECT_THROW(OneEuroFilter(OneEuroParams{}, kNan), std::invalid_argument);
  EXPECT_THROW(OneEuroFilter3{vector_params}, std::invalid_argument);
  EXPECT_THROW(OneEuroFilter3(OneEuroParams3{}, -100.0), std::invalid_argument);
  try {
    OneEuroFilter filter(OneEuroParams{1.0, 0.0, 0.0});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "OneEuroParams: d_cutoff_hz must be finite and > 0 Hz, got 0");
  }
}

// a random walk of stylus positions with jittery, strictly increasing timestamps
struct RandomTrace {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> x;
};

RandomTrace MakeRandomTrace(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> dt(0.0005, 0.0015), step(-0.002, 0.002), jump(-0.05, 0.05);
  RandomTrace trace;
  double t = 0.1;
  Eigen::Vector3d x(0.1, -0.2, 0.05);
  for (int i = 0; i < n; ++i) {
    t += dt(rng);
    for (int a = 0; a < 3; ++a) x[a] += (i % 97 == 0) ? jump(rng) : step(rng);
    trace.t_s.push_back(t);
    trace.x.push_back(x);
  }
  return trace;
}

TEST(OneEuroFilter3Test, PerAxisEqualsThreeScalarFiltersBitForBit) {
  const OneEuroParams axis{0.8, 0.4, 1.5};
  const RandomTrace trace = MakeRandomTrace(20240611, 1000);
  OneEuroFilter3 stamped(OneEuroParams3{axis, OneEuroVectorMode::kPerAxis});
  OneEuroFilter3 fixed(OneEuroParams3{axis, OneEuroVectorMode::kPerAxis}, 1000.0);
  OneEuroFilter s[3] = {OneEuroFilter(axis), OneEuroFilter(axis), OneEuroFilter(axis)};
  OneEuroFilter f[3] = {OneEuroFilter(axis, 1000.0), OneEuroFilter(axis, 1000.0),
                        OneEuroFilter(axis, 1000.0)};
  for (std::size_t i = 0; i < trace.x.size(); ++i) {
    Eigen::Vector3d out_stamped, out_fixed;
    ASSERT_TRUE(stamped.Filter(trace.t_s[i], trace.x[i], &out_stamped).ok());
    ASSERT_TRUE(fixed.Filter(trace.x[i], &out_fixed).ok());
    for (int a = 0; a < 3; ++a) {
      double scalar_stamped = 0.0, scalar_fixed = 0.0;
      ASSERT_TRUE(s[a].Filter(trace.t_s[i], trace.x[i][a], &scalar_stamped).ok());
      ASSERT_TRUE(f[a].Filter(trace.x[i][a], &scalar_fixed).ok());
      ASSERT_EQ(out_stamped[a], scalar_stamped) << "sample " << i << " axis " << a;
      ASSERT_EQ(out_fixed[a], scalar_fixed) << "sample " << i << " axis " << a;
      ASSERT_EQ(stamped.derivative()[a], s[a].derivative());
      ASSERT_EQ(stamped.cutoff_hz()[a], s[a].cutoff_hz());
      ASSERT_EQ(stamped.alpha()[a], s[a].alpha());
    }
  }
  // the axes moved differently, so their cutoffs differ
  EXPECT_NE(stamped.cutoff_hz()[0], stamped.cutoff_hz()[1]);
}

TEST(OneEuroFilter3Test, SharedCutoffFollowsTheSpeedAlongThePath) {
  const OneEuroParams axis{1.0, 0.5, 1.0};
  // motion along x only: the speed norm is |ẋ|, so x filters as the scalar filter does while y
  // and z, standing still, get the same (raised) cutoff
  OneEuroFilter3 shared(OneEuroParams3{axis, OneEuroVectorMode::kSharedCutoff}, 100.0);
  OneEuroFilter3 per_axis(OneEuroParams3{axis, OneEuroVectorMode::kPerAxis}, 100.0);
  OneEuroFilter scalar(axis, 100.0);
  for (int i = 0; i < kSineCount; ++i) {
    const Eigen::Vector3d x(SineInput(i), 0.2, -0.3);
    Eigen::Vector3d out_shared, out_per_axis;
    double out_scalar = 0.0;
    ASSERT_TRUE(shared.Filter(x, &out_shared).ok());
    ASSERT_TRUE(per_axis.Filter(x, &out_per_axis).ok());
    ASSERT_TRUE(scalar.Filter(x[0], &out_scalar).ok());
    EXPECT_DOUBLE_EQ(out_shared[0], out_scalar);
    EXPECT_EQ(out_shared[1], 0.2);
    EXPECT_EQ(shared.cutoff_hz()[0], shared.cutoff_hz()[1]);
    EXPECT_EQ(shared.cutoff_hz()[0], shared.cutoff_hz()[2]);
    EXPECT_EQ(per_axis.cutoff_hz()[1], 1.0);
  }
  EXPECT_GT(shared.cutoff_hz()[1], 2.0);

  // along the diagonal the speed norm is √3 times each axis' speed: a scalar filter with √3·β
  OneEuroFilter3 diagonal(OneEuroParams3{axis, OneEuroVectorMode::kSharedCutoff}, 100.0);
  OneEuroFilter scaled(OneEuroParams{1.0, 0.5 * std::sqrt(3.0), 1.0}, 100.0);
  for (int i = 0; i < kSineCount; ++i) {
    Eigen::Vector3d out;
    double out_scaled = 0.0;
    ASSERT_TRUE(diagonal.Filter(Eigen::Vector3d::Constant(SineInput(i)), &out).ok());
    ASSERT_TRUE(scaled.Filter(SineInput(i), &out_scaled).ok());
    EXPECT_NEAR(out[0], out_scaled, kTol);
    EXPECT_NEAR(diagonal.cutoff_hz()[2], scaled.cutoff_hz(), kTol);
  }
}

TEST(OneEuroFilter3Test, RejectsTheWholeVectorOnAnyNonFiniteComponent) {
  OneEuroFilter3 filter;
  Eigen::Vector3d out;
  ASSERT_TRUE(filter.Filter(0.0, Eigen::Vector3d(1, 2, 3), &out).ok());
  ASSERT_TRUE(filter.Filter(0.01, Eigen::Vector3d(1.1, 2, 3), &out).ok());
  const Eigen::Vector3d last = out;
  EXPECT_EQ(filter.Filter(0.02, Eigen::Vector3d(1.2, kNan, 3), &out).code,
            StatusCode::kNonFiniteInput);
  EXPECT_EQ(out, last);
  EXPECT_EQ(filter.Filter(kInf, Eigen::Vector3d(1.2, 2, 3), &out).code,
            StatusCode::kNonFiniteInput);
  EXPECT_EQ(filter.Filter(0.01, Eigen::Vector3d(1.2, 2, 3), &out).code, StatusCode::kStaleInput);
  EXPECT_EQ(out, last);
  EXPECT_EQ(filter.value(), last);
  filter.Reset();
  EXPECT_FALSE(filter.initialized());
}

TEST(OneEuroFilterTest, NoAllocationPerSample) {
  OneEuroFilter stamped;
  OneEuroFilter fixed(OneEuroParams{}, 1000.0);
  OneEuroFilter3 per_axis;
  OneEuroFilter3 shared(OneEuroParams3{{}, OneEuroVectorMode::kSharedCutoff}, 1000.0);
  const RandomTrace trace = MakeRandomTrace(7, 1000);
  double out = 0.0;
  Eigen::Vector3d out3;
  teleop::testing::AllocationCounter counter;
  for (std::size_t i = 0; i < trace.x.size(); ++i) {
    stamped.Filter(trace.t_s[i], trace.x[i][0], &out);
    fixed.Filter(trace.x[i][1], &out);
    per_axis.Filter(trace.t_s[i], trace.x[i], &out3);
    shared.Filter(trace.x[i], &out3);
  }
  stamped.Filter(0.0, kNan, &out);  // the rejections too
  per_axis.Filter(0.0, trace.x[0], &out3);
  stamped.Reset();
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace teleop
