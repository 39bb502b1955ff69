# The workers: a Deployment of stateless pods, each one `morphogrid
# worker` with 2 evaluator processes (its CPU request). Grow and shrink
# with `kubectl scale deployment/morphogrid-worker --replicas=N`: a new
# pod announces itself to the coordinator and gets work within seconds; a
# removed pod drains (SIGTERM) and the coordinator re-issues whatever it
# did not return.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: morphogrid-worker
  labels:
    app.kubernetes.io/name: morphogrid
    app.kubernetes.io/component: worker
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: morphogrid
      app.kubernetes.io/component: worker
  template:
    metadata:
      labels:
        app.kubernetes.io/name: morphogrid
        app.kubernetes.io/component: worker
    spec:
      # Longer than --drain-timeout: the batches in hand are finished.
      terminationGracePeriodSeconds: 90
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001  # the identity Secret's files: group-readable by the worker
        seccompProfile:
          type: RuntimeDefault
      initContainers:
        # Cyclone DDS resolves its peers once, when the worker starts:
        # start it only once the coordinator's name resolves.
        - name: wait-for-coordinator
          image: morphogrid:0.1.0
          command:
            - /bin/sh
            - -c
            - until getent hosts morphogrid-coordinator-0.morphogrid-coordinator; do echo "waiting for morphogrid-coordinator-0"; sleep 2; done
          resources:
            requests:
              cpu: 10m
              memory: 16Mi
          securityContext:
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
      containers:
        - name: worker
          image: morphogrid:0.1.0
          args:
            - worker
            - --procs
            - "2"
            - --drain-timeout
            - "60"
            - --domain
            - "0"
          env:
            - name: CYCLONEDDS_URI
              value: file:///etc/morphogrid/dds.xml
            # DDS Security (docs/security.md): the workers' identity, from
            # the Secret morphogrid-worker-identity; the workers serve under
            # its name, the only one its permissions allow.
            - name: MORPHOGRID_SECURITY
              value: /etc/morphogrid-identity
          # Liveness: a worker exits by itself when it cannot work (exit 1,
          # every evaluator process gone), and a busy one is never probed
          # for its load. What it cannot see is the coordinator pod coming
          # back on another address (its peer was resolved at start): the
          # probe records the coordinator's address when it first runs in
          # this container and fails when the name resolves to another, so
          # the kubelet restarts the worker, which resolves it anew.
          livenessProbe:
            exec:
              command:
                - /bin/sh
                - -c
                - >-
                  a=$(getent hosts morphogrid-coordinator-0.morphogrid-coordinator | cut -d' ' -f1);
                  [ -n "$a" ] || exit 0;
                  [ -s /tmp/coordinator-address ] || echo "$a" > /tmp/coordinator-address;
                  [ "$(cat /tmp/coordinator-address)" = "$a" ]
            initialDelaySeconds: 5
            periodSeconds: 15
            timeoutSeconds: 5
            failureThreshold: 2
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: dds
              mountPath: /etc/morphogrid
              readOnly: true
            - name: identity
              mountPath: /etc/morphogrid-identity
              readOnly: true
      volumes:
        - name: dds
          configMap:
            name: morphogrid-dds
        # kubectl create secret generic morphogrid-worker-identity --from-file=PKI/identities/NAME/
        - name: identity
          secret:
            secretName: morphogrid-worker-identity
            defaultMode: 0440
