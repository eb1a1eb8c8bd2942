"""The exchange files of `ragmop simulate --out` (trajectory.oem, ground-track.kml) and
the instantaneous impact point columns, checked from outside against physics."""

import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import ragmop
from conftest import DEMO, SAMPLE, cli


@pytest.fixture(scope="module")
def sample_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("sample")
    case = ragmop.Case.load(SAMPLE).set("/launch/epoch_utc", "2031-07-16T13:32:00.25Z")
    path = out / "case.json"
    path.write_text(json.dumps(case.to_dict()))
    cli("simulate", path, "--out", out, "--quiet")
    return out


def elements(r, v, mu):
    """Two-body eccentricity, apsis radii and inclination to z of an inertial state."""
    h = np.cross(r, v)
    e = np.cross(v, h) / mu - r / np.linalg.norm(r)
    p = h @ h / mu
    ecc = np.linalg.norm(e)
    return ecc, p / (1 - ecc), p / (1 + ecc), math.degrees(math.acos(h[2] / np.linalg.norm(h)))


def test_oem_metadata_and_segments(sample_out):
    oem = ragmop.read_oem(sample_out / "trajectory.oem")
    assert oem["header"]["CCSDS_OEM_VERS"] == "2.0"
    powered, insertion = oem["segments"]
    for seg in (powered, insertion):
        m = seg["metadata"]
        assert m["CENTER_NAME"] == "EARTH" and m["REF_FRAME"] == "TEME" and m["TIME_SYSTEM"] == "UTC"
        assert m["OBJECT_NAME"] == ragmop.Case.load(SAMPLE).name
        assert m["START_TIME"] == seg["epochs"][0] and m["STOP_TIME"] == seg["epochs"][-1]
    assert powered["metadata"]["INTERPOLATION"] == "HERMITE"
    assert powered["epochs"][0] == "2031-07-16T13:32:00.250000"  # lift-off at launch.epoch_utc
    assert powered["epochs"] == sorted(set(powered["epochs"]))   # one state per epoch, in order
    assert len(insertion["states"]) == 1
    # The last powered state is the insertion state (same epoch, same numbers).
    assert powered["epochs"][-1] == insertion["epochs"][0]
    assert powered["states"][-1] == insertion["states"][0]


def test_oem_insertion_state_propagated_two_body_has_the_summarys_orbit(sample_out):
    # The OEM's insertion state, propagated 3000 s (over half an orbit) by classical RK4
    # at 0.5 s steps, keeps the conic of summary.json (two-body elements are constants of
    # the motion): eccentricity, apogee and perigee altitude over RE, inclination to the
    # pole (TEME z). Tolerances: RK4 truncation (~1e-9 in energy) and the km digits.
    summary = json.loads((sample_out / "summary.json").read_text())
    case = ragmop.Case.load(SAMPLE).to_dict()
    mu = case.get("earth", {}).get("mu_m3_s2", 3.986032e14)
    re = case.get("earth", {}).get("equatorial_radius_m", 6378165.0)
    state = np.array(ragmop.read_oem(sample_out / "trajectory.oem")["segments"][1]["states"][0]) * 1000.0

    def f(y):
        r = y[:3]
        return np.concatenate([y[3:], -mu * r / np.linalg.norm(r) ** 3])

    y, h = state.copy(), 0.5
    for _ in range(6000):
        k1 = f(y); k2 = f(y + 0.5 * h * k1); k3 = f(y + 0.5 * h * k2); k4 = f(y + h * k3)
        y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert np.linalg.norm(y[:3] - state[:3]) > 1e6  # it did move (over 1000 km)
    ecc, ra, rp, inc = elements(y[:3], y[3:], mu)
    inj = summary["injection"]
    assert ecc == pytest.approx(inj["eccentricity"], abs=1e-8)
    assert ra - re == pytest.approx(inj["apogee_altitude_m"], abs=0.05)
    assert rp - re == pytest.approx(inj["perigee_altitude_m"], abs=0.05)
    assert inc == pytest.approx(inj["inclination_deg"], abs=1e-9)


def test_kml_track_iip_and_event_placemarks(sample_out):
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    root = ET.parse(sample_out / "ground-track.kml").getroot()
    names = [n.text for n in root.iterfind(".//k:Placemark/k:name", ns)]
    assert {"Ground track", "Flight path", "Instantaneous impact point"} <= set(names)
    flight = ragmop.simulate(ragmop.Case.load(SAMPLE))
    dense_events = [e for e in flight.dense["event"] if e]
    points = root.findall(".//k:Folder/k:Placemark", ns)
    assert len(points) == len(dense_events)
    assert points[-1].find("k:name", ns).text == "INJECTION"
    # Coordinates are lon,lat,alt of the dense rows (9 decimals of a degree).
    track = root.find(".//k:Placemark[k:name='Ground track']//k:coordinates", ns).text.split()
    lon, lat, _ = map(float, track[0].split(","))
    assert lon == pytest.approx(flight.dense["longitude_deg"][0], abs=1e-9)
    assert lat == pytest.approx(flight.dense["geodetic_latitude_deg"][0], abs=1e-9)


def test_iip_of_a_vertical_launch_is_the_pad():
    # A vertical flight over a spherical, non-rotating earth without wind: the velocity
    # stays along the radius, so the vacuum arc from every state falls back on the pad.
    # 1e-9 deg is 0.1 mm on the ground.
    doc = ragmop.Case.load(DEMO).to_dict()
    del doc["optimization"]  # its parameters are points of the pitch tables replaced below
    case = ragmop.Case(doc)
    case.set("/earth", {"model": "spherical", "rotation_rate_rad_s": 0.0})
    for s in range(len(case.get("/stages"))):
        case.set(f"/stages/{s}/pitch", {"order": 0, "time_s": [0.0], "angle_deg": [0.0]})
    flight = ragmop.simulate(case)
    lat, lon = flight.dense["iip_geodetic_latitude_deg"], flight.dense["iip_longitude_deg"]
    down = np.isfinite(lat)
    assert down.sum() > 10
    assert np.max(np.abs(lat[down] - case.get("/launch/geodetic_latitude_deg"))) < 1e-9
    assert np.max(np.abs(lon[down] - case.get("/launch/longitude_deg"))) < 1e-9
    assert flight["altitude_m"][-1] > 50e3  # it did fly up


def test_iip_of_the_ascent_starts_at_the_pad_and_moves_downrange():
    flight = ragmop.simulate(ragmop.Case.load(SAMPLE))
    case = ragmop.Case.load(SAMPLE)
    assert flight["iip_geodetic_latitude_deg"][0] == pytest.approx(case.get("/launch/geodetic_latitude_deg"), abs=1e-6)
    assert flight["iip_longitude_deg"][0] == pytest.approx(case.get("/launch/longitude_deg"), abs=1e-6)
    lon = flight["iip_longitude_deg"]
    assert np.nanmax(lon) > case.get("/launch/longitude_deg") + 1.0  # eastward launch: downrange is east
    if flight.summary["injection"]["perigee_altitude_m"] > 0:
        assert math.isnan(lon[-1])  # in orbit: the arc does not come down


def gmst_deg(year, month, day, seconds_of_day):
    """IAU 1982 GMST (Vallado, Fundamentals of Astrodynamics, eq. 3-47), UT1 = UTC."""
    a = (14 - month) // 12
    y, m = year + 4800 - a, month + 12 * a - 3
    jdn = day + (153 * m + 2) // 5 + 365 * y + y // 4 - y // 100 + y // 400 - 32045  # Julian day number at noon
    jd = jdn - 0.5 + seconds_of_day / 86400.0
    t = (jd - 2451545.0) / 36525.0
    s = 67310.54841 + (876600.0 * 3600.0 + 8640184.812866) * t + 0.093104 * t * t - 6.2e-6 * t ** 3
    return (s % 86400.0) / 240.0


def test_gmst_reference_matches_vallado():
    # Vallado Example 3-5: 1992-08-20 12:14 UT1, GMST = 152.578787810 deg.
    assert gmst_deg(1992, 8, 20, 12 * 3600 + 14 * 60) == pytest.approx(152.578787810, abs=1e-6)


def test_oem_frame_puts_the_pad_at_gmst_plus_longitude(sample_out):
    # TEME at lift-off: the pad's right ascension is the launch meridian's, GMST(epoch) +
    # east longitude, and its declination its geocentric latitude (the OEM's first state).
    x, y, z = ragmop.read_oem(sample_out / "trajectory.oem")["segments"][0]["states"][0][:3]
    case = ragmop.Case.load(SAMPLE)
    ra = math.degrees(math.atan2(y, x)) % 360.0
    want = (gmst_deg(2031, 7, 16, 13 * 3600 + 32 * 60 + 0.25) + case.get("/launch/longitude_deg")) % 360.0
    assert ra == pytest.approx(want, abs=1e-6)  # 1e-6 deg: the reference formula evaluated in one JD double
    flight = ragmop.simulate(case)
    assert math.degrees(math.asin(z / math.sqrt(x * x + y * y + z * z))) == pytest.approx(
        flight["geocentric_latitude_deg"][0], abs=1e-9)
