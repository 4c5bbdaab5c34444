"""Earth models: reference frames (:mod:`.frames`) and WGS-84 geodesy (:mod:`.geodesy`)."""
from lvmdo.earth.frames import (  # noqa: F401
    SITE_DEFINITIONS,
    cart_to_spherical,
    ecef_spherical_to_eci,
    ecef_to_eci,
    eci_to_ecef,
    eci_to_ecef_spherical,
    launch_state,
    launch_theta_g0,
    local_horizon_basis,
    r_i2l,
    relative_velocity,
    spherical_to_cart,
)
from lvmdo.earth.geodesy import (  # noqa: F401
    downrange,
    ecef_to_geodetic,
    ellipsoid_radius,
    geocentric_to_geodetic_lat,
    geodetic_altitude,
    geodetic_to_ecef,
    geodetic_to_geocentric_lat,
    ground_distance,
)
