# bad: block mappings 17 deep
# line: 20
# expect: YAML nested deeper than 16 levels
k0:
  k1:
    k2:
      k3:
        k4:
          k5:
            k6:
              k7:
                k8:
                  k9:
                    k10:
                      k11:
                        k12:
                          k13:
                            k14:
                              k15:
                                k16: 1
