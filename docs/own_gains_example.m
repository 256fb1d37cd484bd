% An example of a user's own Controller I for aftc (docs/own_gains.md): skyhook damping at each
% body corner (uf = -c (zs' - a phi'), ur = -c (zs' + b phi')) through a first-order low pass,
% written continuous (K.yaml) and sampled by ZOH at the loop rate (Kd.yaml).
%   octave --no-gui --eval "addpath('docs'); own_gains_example"
pkg load control
c = 1500;                  % N s/m
a = 1.2; b = 1.5;          % CG to the axles [m] (deploy/config/vehicle.yaml)
wc = 2 * pi * 20;          % low-pass corner [rad/s]
D = -c * [1, -a, 0, 0; 1, b, 0, 0];
K = ss(-wc * eye(2), wc * D, eye(2), zeros(2, 4));  % order 2, DC gain D
aftc_write_controller(K, 'K.yaml');
aftc_write_controller(c2d(K, 1e-3, 'zoh'), 'Kd.yaml');   % 1000 Hz, the default loop rate
