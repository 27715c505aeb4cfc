% The Sussman anomaly: c on a; a and b on the table. Goal: on(a,b), on(b,c).
holds(on(c,a),0). holds(ontable(a),0). holds(ontable(b),0).
holds(clear(c),0). holds(clear(b),0). holds(handempty,0).
block(a). block(b). block(c).
