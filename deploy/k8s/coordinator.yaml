# The coordinator: a StatefulSet of one replica, so that its pod has a
# stable name (morphogrid-coordinator-0) and DNS name for the workers'
# DDS peer list, and its database a volume of its own that follows it.
# Never more than one replica: one coordinator per database.
#
# The headless Service gives the pod its DNS name. publishNotReadyAddresses:
# the name exists as soon as the pod has an address, before it is ready.
apiVersion: v1
kind: Service
metadata:
  name: morphogrid-coordinator
  labels:
    app.kubernetes.io/name: morphogrid
    app.kubernetes.io/component: coordinator
spec:
  clusterIP: None
  publishNotReadyAddresses: true
  selector:
    app.kubernetes.io/name: morphogrid
    app.kubernetes.io/component: coordinator
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: morphogrid-coordinator
  labels:
    app.kubernetes.io/name: morphogrid
    app.kubernetes.io/component: coordinator
spec:
  serviceName: morphogrid-coordinator
  replicas: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: morphogrid
      app.kubernetes.io/component: coordinator
  template:
    metadata:
      labels:
        app.kubernetes.io/name: morphogrid
        app.kubernetes.io/component: coordinator
    spec:
      # SIGTERM: the coordinator commits every step already applied and
      # exits (130); the next pod continues from that commit.
      terminationGracePeriodSeconds: 120
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: coordinator
          image: morphogrid:0.1.0
          # The image's entrypoint is `morphogrid`. --serve: stays up for
          # `morphogrid submit` and `cancel`; --http: the dashboard, on the
          # pod's loopback (kubectl port-forward reaches it).
          args:
            - coordinator
            - --db
            - /var/lib/morphogrid/study.db
            - --domain
            - "0"
            - --serve
            - --http
            - 127.0.0.1:8080
          env:
            - name: CYCLONEDDS_URI
              value: file:///etc/morphogrid/dds.xml
            # DDS Security (docs/security.md): the coordinator's identity,
            # from the Secret morphogrid-coordinator-identity.
            - name: MORPHOGRID_SECURITY
              value: /etc/morphogrid-identity
          # Liveness: no probe. The coordinator exits by itself on every
          # failure it cannot go on from (exit 1; the kubelet starts it
          # again and it resumes from its last commit). A probe could only
          # measure how busy it is, and a long GA step or commit must not
          # get it killed.
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /var/lib/morphogrid
            - name: dds
              mountPath: /etc/morphogrid
              readOnly: true
            - name: tmp
              mountPath: /tmp
            - name: identity
              mountPath: /etc/morphogrid-identity
              readOnly: true
      volumes:
        - name: dds
          configMap:
            name: morphogrid-dds
        # kubectl create secret generic morphogrid-coordinator-identity --from-file=PKI/identities/NAME/
        - name: identity
          secret:
            secretName: morphogrid-coordinator-identity
            defaultMode: 0440
        - name: tmp
          emptyDir: {}
  volumeClaimTemplates:
    - metadata:
        name: data
        labels:
          app.kubernetes.io/name: morphogrid
      spec:
        accessModes: ["ReadWriteOnce"]
        resources:
          requests:
            storage: 10Gi
